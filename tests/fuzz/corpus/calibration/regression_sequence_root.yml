%YAML:1.0ÿÿÿnect1.0
- seed
