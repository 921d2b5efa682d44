"""Studies as data: the YAML schema, its loader and the design of a session."""
