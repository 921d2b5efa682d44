"""The explicit-command baseline robot of the Chaski study: it does what it is told, at once."""
