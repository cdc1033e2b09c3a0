# Keep one pod serving through voluntary disruptions (node drains, upgrades).
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: hpr
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: hpr
