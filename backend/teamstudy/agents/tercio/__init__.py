"""The Tercio co-leader (``agent.type: tercio``): allocates, sequences and re-sequences the kitting team."""
