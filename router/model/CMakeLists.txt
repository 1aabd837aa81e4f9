# The paper's vehicle models: energy per km, vehicles and presets, CC-CV / CP-CV charging.
evr_router_module(model
  SOURCES charging_model.cc energy_model.cc vehicle.cc)
