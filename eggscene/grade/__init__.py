"""Grading a student's `light_term` (`lighting.function`) against the CPU reference."""
