# In: the API from anywhere the cluster routes it, the metrics port only from the monitoring
# namespace. Out: nothing (hpr needs no network of its own: no DNS, no outside calls).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: hpr
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: hpr
  policyTypes: ["Ingress", "Egress"]
  ingress:
    - ports:
        - port: 8080
          protocol: TCP
    - from:
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: monitoring
      ports:
        - port: 9090
          protocol: TCP
  egress: []
