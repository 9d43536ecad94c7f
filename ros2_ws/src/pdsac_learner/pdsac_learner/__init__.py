"""pdsac_learner."""
