"""Evaluation beyond the paper's protocol: the navigation protocol's episodes (navigation),
running either protocol on a policy (protocols), and the statistics over seeds (stats, report).
"""
