"""solidgen: procedural solid modeling over one CSG tree."""
