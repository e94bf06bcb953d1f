"""Placeholder."""
def plan(compiled):
    return None
