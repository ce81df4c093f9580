"""What every layer shares about detections: the class of one the detector would not name.

A detector that is not confident enough reports class ``UNKNOWN_CLASS`` (never a guess);
the KB is told nothing of it and the TMI looks again (``tmi.actions.looking``).
"""

UNKNOWN_CLASS = "unknown"
