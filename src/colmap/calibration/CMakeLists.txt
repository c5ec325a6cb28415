# module calibration: see docs/architecture.md
