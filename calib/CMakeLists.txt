# calib: see ARCHITECTURE.md
