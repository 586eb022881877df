"""coupling.dynamics: the coupled time loop, the fluid-model ladder behind one interface, the
prescribed-motion tank runs, and the safeguards that say when a run cannot be trusted."""
