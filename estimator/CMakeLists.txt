# estimator: see ARCHITECTURE.md
