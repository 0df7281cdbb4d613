"""`vcpp view PLAN_DIR`: a plan drawn as plan.html (plotly, opens offline) and plan.glb (trimesh)."""
