# railvibd --role api: stateless, any number behind the Service.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: railvib-api
  labels: {app: railvib, role: api}
spec:
  replicas: 2
  selector:
    matchLabels: {app: railvib, role: api}
  template:
    metadata:
      labels: {app: railvib, role: api}
    spec:
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: railvibd
          image: railvib:0.1.0
          args: ["--role", "api"]
          ports:
            - {name: http, containerPort: 8080}
          env:
            - name: RAILVIBD_STORE
              valueFrom:
                secretKeyRef: {name: railvib-store, key: url}
            # every client comes through the Service/Ingress: limit at the proxy
            - {name: RAILVIBD_MAX_CONNECTIONS_PER_ADDRESS, value: "0"}
            # per API pod (docs/service.md): the team's total is replicas x this
            - {name: RAILVIBD_RATE, value: "25"}
          readinessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            initialDelaySeconds: 10
            periodSeconds: 20
            failureThreshold: 6 # a database outage is not the pod's fault: do not restart at once
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
          volumeMounts:
            - {name: data, mountPath: /var/lib/railvib}
      volumes:
        - name: data
          emptyDir: {}
---
apiVersion: v1
kind: Service
metadata:
  name: railvib-api
  labels: {app: railvib, role: api}
spec:
  selector: {app: railvib, role: api}
  ports:
    - {name: http, port: 80, targetPort: http}
