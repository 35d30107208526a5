"""How long a reading of eq. (1) redraws one grain's height (beds/irregular.py, docs/model.md §17.5)."""

MAX_REJECTIONS = 1_000_000  # of one grain's candidate heights, before the attempt is given up
