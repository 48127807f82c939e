"""The trainer (offline coach), the online coaches and the team starter."""
