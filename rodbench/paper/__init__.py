"""Reproduction of the paper (Qin, Zhu, Huang, IJNME 2022): its rods, its curves, its figures.

:mod:`rodbench.paper.rods` and :mod:`rodbench.paper.curves` hold the paper's rods and its four
special target curves (eqs. 17-20, Table 1), which the problem families pose;
:mod:`rodbench.paper.figures` makes the figures (``fig2`` ... ``fig9``) under ``reports/paper/``.
"""
