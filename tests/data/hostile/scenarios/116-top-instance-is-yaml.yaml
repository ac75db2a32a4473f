instance: ../scenarios/valid.yaml
