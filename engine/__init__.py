"""Natura: a Python ECS engine for real-time natural environments."""
