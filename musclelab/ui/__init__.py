"""Dashboards (ipywidgets + bqplot). The only part of musclelab that imports widget libraries."""
