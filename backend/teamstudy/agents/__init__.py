"""Robot teammates that pick actions in a task."""
