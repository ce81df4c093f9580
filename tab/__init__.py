"""Spoken commands to goals: the task classifier and the Test Action Bank (seed 000)."""
