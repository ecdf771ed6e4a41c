# Voluntary disruptions (node drains, upgrades) take down one replica at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: quadify
  labels:
    app.kubernetes.io/name: quadify
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: quadify
