"""hydrone_sim."""
