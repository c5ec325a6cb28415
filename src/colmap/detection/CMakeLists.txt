# module detection: see docs/architecture.md
