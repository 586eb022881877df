"""coupling: the ship and its tank water together, cases, archives and the command line."""
