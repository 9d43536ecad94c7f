# Policy (actor network) weights served by the learner, published reliable + transient local
# so that an actor that starts late receives the latest version at once.

builtin_interfaces/Time stamp # wall time of publication
uint64 version                # strictly increasing policy version (1 = first published)
uint64 learner_updates        # learner gradient updates done when these weights were taken
string architecture           # JSON: {"obs_dim": D, "act_dim": A, "hidden": [256, 256, 256],
                              #  "activation": "relu", "params": [[name, [shape...]], ...]}
                              # an actor rejects weights whose architecture differs from its own
float32[] data                # all parameters concatenated in the order of "params", row-major

# Authentication (pdsac_learner.auth; zero / empty when the graph runs without a key):
uint64 auth_nonce             # random per learner process: actors sign their messages for it
uint8[] signature             # HMAC-SHA256 of (auth_nonce, version, stamp, the fields above);
                              #    empty = unsigned. version 0 with empty data: only announces
                              #    the nonce (no weights yet)
