"""Pure encoders and decoders of the servo controllers' serial protocols (bytes in, bytes out).

* ``maestro``: Pololu Maestro (compact, Pololu and Mini SSC protocols, optional CRC).
* ``ssc32``: Lynxmotion SSC-32 / SSC-32U ASCII commands.

May import: nothing else of the package (stdlib only). Nothing here clamps.
"""
