"""Symbolic manufactured solutions and their source terms (sympy), built on lcverify.model."""
