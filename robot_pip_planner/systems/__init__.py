"""Reconfigurable systems, their explicit state complexes and CAT(0) decisions."""
