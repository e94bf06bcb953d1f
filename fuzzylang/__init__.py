"""fuzzylang."""
