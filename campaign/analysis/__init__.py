"""Analysis of test traces as the methodology does it (pure functions on arrays).

The same functions serve simulated and imported runs: they take ``time_s`` and signals in
per unit and return figures with their units in their names.
"""
