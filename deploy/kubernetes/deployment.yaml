# hpr serve: the FROM-scratch image of deploy/Containerfile. Resources from loadtest/README.md:
# every scenario's peak RSS was 16-20 MiB (the 8 flight slots full, 2 sweeps, slow readers), so
# 64 MiB requested leaves three times that and the limit room for the rows' buffers; a pod
# does its CPU work on all the cores it is given (HPR_WORKER_THREADS=0: one per core).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: hpr
  labels:
    app.kubernetes.io/name: hpr
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: hpr
  template:
    metadata:
      labels:
        app.kubernetes.io/name: hpr
    spec:
      # Longer than HPR_DRAIN_S (10 s): open streams end with an error line, then the process
      # exits 0 before the kubelet's SIGKILL.
      terminationGracePeriodSeconds: 20
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 65532
        runAsGroup: 65532
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: hpr
          image: hpr:latest
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8080
            - name: metrics
              containerPort: 9090
          env:
            - name: HPR_ADDR
              value: "0.0.0.0:8080"
            - name: HPR_METRICS_ADDR
              value: "0.0.0.0:9090"
            - name: HPR_LOG_JSON
              value: "true"
            - name: HPR_DRAIN_S
              value: "10"
          resources:
            requests:
              cpu: "2"
              memory: 64Mi
            limits:
              cpu: "2"
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 1
            failureThreshold: 30
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          readinessProbe:
            # 503 while shutting down or while the workers are wedged (HPR_WEDGED_S).
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
---
apiVersion: v1
kind: Service
metadata:
  name: hpr
  labels:
    app.kubernetes.io/name: hpr
spec:
  selector:
    app.kubernetes.io/name: hpr
  ports:
    - name: http
      port: 80
      targetPort: http
    - name: metrics
      port: 9090
      targetPort: metrics
