"""rolesoccer protocol: what server and clients share, importing nothing else of ours.

* :mod:`protocol.sexp` -- S-expression parser (``parse``, ``parse_many``, ``SexpError``, ``Quoted``)
* :mod:`protocol.numfmt` -- numbers as C++ ostreams print them (``fmt``), ``datagram`` framing
* :mod:`protocol.param_table` -- every server/player parameter: name, type, default, version
* :mod:`protocol.params` -- ``ServerParams``/``PlayerParams``, command line and config files
* :mod:`protocol.player_types` -- heterogeneous player types, exactly as rcssserver draws them
* :mod:`protocol.init_messages` -- ``(server_param ...)``, ``(player_param ...)``,
  ``(player_type ...)`` for each protocol version
* :mod:`protocol.clang` -- the coach language (CLang 7-8): rcssserver's grammar and its printed
  form of a message (``parse``, ``supported``); :mod:`protocol.clang_lex` its flex rules
"""
