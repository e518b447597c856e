"""Penetration of a circular intruder into a quasi-2D EPS bed: simulation glue, features, models.

SI units everywhere inside this package; mm and ms appear only on plots and in the report.
"""
