"""pdsac_actor."""
