"""Simulated participants that play studies through the real HTTP API."""
