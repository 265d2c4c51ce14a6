"""The object database: objects, their point clouds and A/E/F labels, and scenes."""
