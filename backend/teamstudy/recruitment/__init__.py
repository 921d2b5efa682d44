"""Recruitment platforms: MTurk HITs and Prolific links for a study."""
