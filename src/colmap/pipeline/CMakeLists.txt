# module pipeline: see docs/architecture.md
