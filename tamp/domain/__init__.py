"""The shape-sorter domain in plain Python (no Unified Planning, Drake or OpenCV).

``shapes`` (outlines, colours, symmetries), ``scene`` (the table), ``params`` (the belief
parameters), ``actions`` (what a robot does) and ``observations`` (what a world reports),
``instance`` (the JSON contract of docs/domain.md), ``similarity`` (the outline confusion
model), ``generate`` (seeded instances) and ``examples`` (the shipped problems).
"""
