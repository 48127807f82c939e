"""Messages out: see, sense_body, hear, fullstate and the coaches' global view."""
