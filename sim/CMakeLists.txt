# sim: added by the physics-validation work
