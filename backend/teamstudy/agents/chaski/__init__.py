"""Chaski (Shah et al. 2011) as a teammate: the planning layer's executive, on a task's plan."""
