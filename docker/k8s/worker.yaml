# railvibd workers: claim jobs from the PostgreSQL store and run them. No
# Service: they take no requests (--role all only for the /healthz probe).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: railvib-worker
  labels: {app: railvib, role: worker}
spec:
  replicas: 1
  selector:
    matchLabels: {app: railvib, role: worker}
  template:
    metadata:
      labels: {app: railvib, role: worker}
    spec:
      # longer than RAILVIBD_GRACE: running jobs finish or go back to the queue
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: railvibd
          image: railvib:0.1.0
          args: ["--role", "all"]
          ports:
            - {name: http, containerPort: 8080}
          env:
            - name: RAILVIBD_STORE
              valueFrom:
                secretKeyRef: {name: railvib-store, key: url}
            # workers x job threads = the CPU request
            - {name: RAILVIBD_WORKERS, value: "2"}
            - {name: RAILVIBD_JOB_THREADS, value: "1"}
            - {name: RAILVIBD_JOB_MEMORY, value: "1536"}
            - {name: RAILVIBD_GRACE, value: "30"}
            - {name: RAILVIBD_LEASE, value: "10"}
          readinessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            initialDelaySeconds: 10
            periodSeconds: 20
            failureThreshold: 6
          resources:
            # two jobs of up to --job-memory each, and the daemon
            requests: {cpu: "2", memory: 3Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: cache, mountPath: /var/lib/railvib}
      volumes:
        - name: cache # the local table cache (cache.db): rebuildable, and refilled from the database
          emptyDir: {sizeLimit: 8Gi}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: railvib-worker
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: railvib-worker
  minReplicas: 1
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300 # a pod scaled down gives its running jobs back: not too eagerly
