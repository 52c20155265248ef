"""Reports: a renderer-neutral document rendered to markdown, the plots, and the writers of
each command's result folder."""
