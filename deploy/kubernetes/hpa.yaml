# Flights and sweeps are CPU-bound: scale on CPU. A sweep holds its cores for seconds, so the
# scale-down waits five minutes to avoid flapping between sweeps.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: hpr
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: hpr
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
