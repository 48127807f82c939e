"""The world state and the pure step: dash, turn, kick, tackle, catch, move, collisions, stamina."""
