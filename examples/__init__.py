"""Worked examples of drillctl's Python interfaces (a user's controller, the API)."""
