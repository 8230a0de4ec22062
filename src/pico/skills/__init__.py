"""Skills: pure functions over one scan's arrays (the seed's repulsion, angle correction,
wall follower, lanes and openings, the swept outline, stall detection). No IO, no clock."""
