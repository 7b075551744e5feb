# Kubernetes Deployment + Service for setup-planner-server (docs/DEPLOY.md).
# Replicas are stateless: every request carries its whole mesh. gRPC keeps one long-lived HTTP/2
# connection per client, so a plain ClusterIP (L4) Service pins each client to one pod; use a
# gRPC-aware (L7) balancer, a service mesh, or client-side round robin over the headless Service
# below (dns:///setup-planner-headless:50051 with the round_robin policy).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: setup-planner
  labels: {app: setup-planner}
spec:
  replicas: 3
  selector:
    matchLabels: {app: setup-planner}
  template:
    metadata:
      labels: {app: setup-planner}
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: server
          image: setup-planner:dev
          args: ["--listen", "0.0.0.0:50051", "--max-message-mb", "64",
                 "--max-concurrent", "4", "--max-faces", "5000000",
                 "--shutdown-grace-seconds", "20"]
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
          # Native gRPC probes (Kubernetes >= 1.24) call grpc.health.v1.Health/Check.
          readinessProbe:
            grpc: {port: 50051, service: setupplanner.v1.SetupPlanner}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 5
            periodSeconds: 15
            failureThreshold: 4
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
---
apiVersion: v1
kind: Service
metadata:
  name: setup-planner
spec:
  selector: {app: setup-planner}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, appProtocol: grpc}
---
# Headless: DNS returns every ready pod, for client-side round robin.
apiVersion: v1
kind: Service
metadata:
  name: setup-planner-headless
spec:
  clusterIP: None
  selector: {app: setup-planner}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, appProtocol: grpc}
