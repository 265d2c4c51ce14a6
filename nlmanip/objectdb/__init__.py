"""The object database: objects, their point clouds and A/E/F labels, and scenes."""

#: A mesh's up axis as `nlmanip objects add --up` takes it (the database's up is +z).
UP_AXES = ("x", "y", "z", "-x", "-y", "-z")
