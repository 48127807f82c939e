"""Datagrams in: UDP endpoints, clients, and the init and command grammars."""
