"""Problem → NLP (transcription), IPOPT (settings, statuses, the run) and the Solution."""
