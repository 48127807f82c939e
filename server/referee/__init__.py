"""The referees, one module per rcssserver referee, called in rcssserver's order."""
