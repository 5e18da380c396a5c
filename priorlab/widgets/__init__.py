"""The notebooks' interactive widgets, one module per experiment (a face of the library).

Each widget body is a function that builds an ``ipywidgets`` box: its sliders and buttons call
the experiment's own runners and figures, so a widget computes nothing that the library does
not also compute headless. The modules import ``ipywidgets`` only when a widget is built.
"""
