"""knowplan."""
