"""The only layer that joins studies, tasks, agents and the database."""
