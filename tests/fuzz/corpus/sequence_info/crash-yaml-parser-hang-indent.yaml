%YAML:1.0
 m: 1
-}
-