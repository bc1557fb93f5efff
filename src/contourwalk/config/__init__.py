"""Configuration: the user files' schemas (pydantic), YAML reading, errors, paths, atomic writes."""
