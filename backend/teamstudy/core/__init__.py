"""Settings and errors shared by every layer above the algorithms."""
