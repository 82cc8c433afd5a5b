"""The C generator: jinja2 templates that emit a CyberSim-compatible controller from a chart."""
