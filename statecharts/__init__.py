"""Statecharts: the thesis charts (YAML, sismic format), the parsed chart model every consumer reads,
the loader with composition and checks, diagram rendering and model analysis."""
