# module plotting: see docs/architecture.md
