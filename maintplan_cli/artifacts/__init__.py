"""The artifact layer: envelope, per-kind models, reading, writing, validation."""
