"""Algorithms shared by the first-party plugins (GA, kinematics, covers, tours): a library, not a plugin.

It registers no stage and is not an entry point; plugins import its modules directly
(``from vcpp_algorithms.rkga import minimise``) since plugins may not import each other. It
depends only on the public ``vcpp`` API; the core (``vcpp/``) never imports it. The package
imports nothing at load, so ``vcpp --help`` stays light.
"""
