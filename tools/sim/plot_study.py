#!/usr/bin/env python3
"""Plots of the isa-sim study (filled in next)."""
