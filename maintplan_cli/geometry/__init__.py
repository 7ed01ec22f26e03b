"""Shared geometry: tolerances, poses and transforms, sphere sampling, mesh helpers."""
