"""What the notebooks say about their runs, computed from the runs.

One module per notebook (``nb01`` ... ``nb06``): functions that take a run's results (the
DataFrames and values the notebook computed) and return a :class:`~priorlab.prose.Prose`
paragraph, which the notebook shows (``.show()``). Every number, comparison, count and verdict
in them is filled from the results, so that the words follow a student's change of setting;
text that holds for every setting stays in the notebook's Markdown.
"""
